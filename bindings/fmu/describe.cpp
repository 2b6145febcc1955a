// Writes the wheel FMU's modelDescription.xml (FMI 2.0) from the same variable table and defaults
// that the binary uses (wheel_fmu.hpp): terra_fmu_describe OUT.xml
#include <cstdio>
#include <exception>
#include <fstream>
#include <string>

#include <fmt/format.h>

#include "wheel_fmu.hpp"

namespace {

using terra::fmu::Causality;
using terra::fmu::Type;

auto escape(const std::string& s) -> std::string {
  std::string o;
  for (const char c : s) {
    switch (c) {
      case '&': o += "&amp;"; break;
      case '<': o += "&lt;"; break;
      case '>': o += "&gt;"; break;
      case '"': o += "&quot;"; break;
      default: o += c;
    }
  }
  return o;
}

auto xml() -> std::string {
  const auto& vars = terra::fmu::variables();
  const terra::fmu::Values start = terra::fmu::default_values();
  std::string o;
  o += "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n";
  o += fmt::format(
      "<fmiModelDescription fmiVersion=\"2.0\" modelName=\"terra_wheel\" guid=\"{}\"\n"
      "  description=\"terra {}: a wheel on soft soil (Bekker-Wong-Janosi; drawbar pull, torque and sinkage from the "
      "load and the slip)\"\n"
      "  author=\"terra\" version=\"{}\" generationTool=\"terra_fmu_describe\" variableNamingConvention=\"structured\" "
      "numberOfEventIndicators=\"0\">\n",
      terra::fmu::guid(), TERRA_VERSION, TERRA_VERSION);
  o += "  <ModelExchange modelIdentifier=\"terra_wheel\" canNotUseMemoryManagementFunctions=\"true\" "
       "canGetAndSetFMUstate=\"false\" canSerializeFMUstate=\"false\" providesDirectionalDerivative=\"false\" "
       "canBeInstantiatedOnlyOncePerProcess=\"false\" completedIntegratorStepNotNeeded=\"true\"/>\n";
  o += "  <CoSimulation modelIdentifier=\"terra_wheel\" canHandleVariableCommunicationStepSize=\"true\" "
       "canInterpolateInputs=\"false\" maxOutputDerivativeOrder=\"0\" canRunAsynchronuously=\"false\" "
       "canBeInstantiatedOnlyOncePerProcess=\"false\" canNotUseMemoryManagementFunctions=\"true\" "
       "canGetAndSetFMUstate=\"false\" canSerializeFMUstate=\"false\" providesDirectionalDerivative=\"false\"/>\n";
  o += "  <LogCategories>\n"
       "    <Category name=\"logStatusWarning\" description=\"a solve that failed (status output not 0)\"/>\n"
       "    <Category name=\"logStatusError\" description=\"a parameter or call refused\"/>\n"
       "  </LogCategories>\n";
  o += "  <DefaultExperiment startTime=\"0\" stopTime=\"1\" stepSize=\"0.001\"/>\n";
  o += "  <ModelVariables>\n";
  std::string inputs, outputs;  // 1-based indices
  for (std::size_t k = 0; k < vars.size(); ++k) {
    const auto& v = vars[k];
    const char* causality = v.causality == Causality::parameter ? "parameter"
                            : v.causality == Causality::input   ? "input"
                                                                : "output";
    const char* variability = v.causality == Causality::parameter ? "fixed"
                              : v.type == Type::real              ? "continuous"
                                                                  : "discrete";
    const std::string initial = v.causality == Causality::parameter ? " initial=\"exact\""
                                : v.causality == Causality::output  ? " initial=\"calculated\""
                                                                    : "";
    o += fmt::format("    <ScalarVariable name=\"{}\" valueReference=\"{}\" causality=\"{}\" variability=\"{}\"{} "
                     "description=\"{}\">\n",
                     escape(v.name), v.vr, causality, variability, initial, escape(v.description));
    const bool has_start = v.causality != Causality::output;
    switch (v.type) {
      case Type::real:
        o += has_start ? fmt::format("      <Real start=\"{}\"/>\n", v.get(start)) : "      <Real/>\n";
        break;
      case Type::integer:
        o += fmt::format("      <Integer min=\"{}\" max=\"{}\"{}/>\n", static_cast<long>(v.min), static_cast<long>(v.max),
                         has_start ? fmt::format(" start=\"{}\"", static_cast<long>(v.get(start))) : "");
        break;
      case Type::boolean:
        o += fmt::format("      <Boolean start=\"{}\"/>\n", v.get(start) != 0.0 ? "true" : "false");
        break;
      case Type::string:
        o += fmt::format("      <String start=\"{}\"/>\n", escape(v.get_string(start)));
        break;
    }
    o += "    </ScalarVariable>\n";
    const std::string index = std::to_string(k + 1);
    if (v.causality == Causality::input) inputs += (inputs.empty() ? "" : " ") + index;
    if (v.causality == Causality::output) outputs += index + " ";
  }
  o += "  </ModelVariables>\n";
  o += "  <ModelStructure>\n    <Outputs>\n";
  std::string initial;
  for (std::size_t p = 0, q; (q = outputs.find(' ', p)) != std::string::npos; p = q + 1) {
    const std::string index = outputs.substr(p, q - p);
    o += fmt::format("      <Unknown index=\"{}\" dependencies=\"{}\"/>\n", index, inputs);
    initial += fmt::format("      <Unknown index=\"{}\"/>\n", index);  // on every known: inputs and parameters
  }
  o += "    </Outputs>\n    <InitialUnknowns>\n" + initial + "    </InitialUnknowns>\n  </ModelStructure>\n";
  o += "</fmiModelDescription>\n";
  return o;
}

}  // namespace

auto main(int argc, char** argv) -> int {
  if (argc != 2) {
    std::fprintf(stderr, "usage: terra_fmu_describe OUT.xml\n");
    return 2;
  }
  try {
    const std::string text = xml();
    const std::string tmp = std::string(argv[1]) + ".tmp";
    {
      std::ofstream f(tmp, std::ios::binary);
      f << text;
      if (!f) throw std::runtime_error("cannot write " + tmp);
    }
    if (std::rename(tmp.c_str(), argv[1]) != 0) throw std::runtime_error(std::string("cannot rename to ") + argv[1]);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "terra_fmu_describe: %s\n", e.what());
    return 1;
  }
  return 0;
}
