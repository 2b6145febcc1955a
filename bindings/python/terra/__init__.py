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
