# The package terra around the extension terra._terra (bindings/python/terra_python.cpp): everything
# is re-exported here, the docstring and version included. Installed (pip, the .deb), the package
# carries its model files in terra/models, and Model.default() and models_dir are there; in the
# build tree (PYTHONPATH=build/python, no terra/models) they are the source tree's models/.
import os as _os

from . import _terra
from ._terra import *  # noqa: F401,F403

__version__ = _terra.__version__
__doc__ = _terra.__doc__
__all__ = [_n for _n in dir(_terra) if not _n.startswith("_")]

_package_models = _os.path.join(_os.path.dirname(_os.path.abspath(__file__)), "models")
if _os.path.isdir(_package_models):
    _terra._set_models_dir(_package_models)
models_dir = _terra.models_dir

# terra.Model, not terra._terra.Model, in reprs, help() and pickles: the public name
for _n in __all__:
    try:
        getattr(_terra, _n).__module__ = __name__
    except (AttributeError, TypeError):
        pass
del _n


def bundled():
    """The bundled model files by kind: {'soils': ['clayey_soil', 'dry_sand', ...], 'wheels': [...],
    'contact': [...]} (the names Model.named takes; the files are under models_dir)."""
    out = {}
    for kind in ("soils", "wheels", "contact"):
        d = _os.path.join(models_dir, kind)
        out[kind] = sorted(f[:-5] for f in _os.listdir(d) if f.endswith(".toml")) if _os.path.isdir(d) else []
    return out


def _named(soil="dry_sand", wheel="205_55_R16_slick", contact="seed_paper", set=()):
    """A model of bundled files by name, e.g. Model.named(soil="lete_sand", wheel="205_55_R16_treaded");
    the defaults are Model.default()'s. `set` as Model.from_files'. A name that is not bundled raises
    ValueError listing the bundled ones."""
    files = []
    names = bundled()
    for kind, name in (("soils", soil), ("wheels", wheel), ("contact", contact)):
        if name not in names[kind]:
            raise ValueError(f"field '{kind[:-1] if kind != 'contact' else kind}' = '{name}': must be a bundled "
                             f"{kind} file, one of {', '.join(names[kind])} (in {_os.path.join(models_dir, kind)})")
        files.append(_os.path.join(models_dir, kind, name + ".toml"))
    return Model.from_files(files, set=list(set))


Model.named = staticmethod(_named)  # noqa: F405 (Model comes from _terra)
__all__ += ["bundled"]
