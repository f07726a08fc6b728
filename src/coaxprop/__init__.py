"""coaxprop: blade element momentum theory with swirl for propellers, coaxial pairs and wingtip
pushers. See README.md and docs/architecture.md."""
from .api import solve_case
from .errors import CaseError, ConvergenceError
from .sweep import sweep

__all__ = ["solve_case", "sweep", "CaseError", "ConvergenceError", "__version__"]
__version__ = "0.1.0"
