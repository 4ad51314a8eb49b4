"""VBI Explorer's solver: dynamic interaction between heavy vehicles and highway bridges.

Implements the method of M. F. Green and D. Cebon (1997), "Dynamic interaction
between heavy vehicles and highway bridges", Computers & Structures 62(2),
253–264: a modal bridge whose response to moving wheel loads is an FFT
convolution of modal impulse responses, a lumped-parameter vehicle, and the
paper's iterative coupling, beside an exact monolithic solve.

Pure numerics: numpy and scipy only.
"""

from .bridge import ModalBridge
from .case import Case
from .crossing import Crossing
from .guideline import THRESHOLD, Guideline, guideline
from .profile import Sampled, Smooth, Step
from .results import Result, error_measures
from .simulate import METHODS, simulate, simulate_crossing
from .vehicle import LumpedVehicle

__version__ = "0.1.0"

__all__ = [
    "Case",
    "Crossing",
    "Guideline",
    "LumpedVehicle",
    "METHODS",
    "ModalBridge",
    "Result",
    "Sampled",
    "Smooth",
    "Step",
    "THRESHOLD",
    "error_measures",
    "guideline",
    "simulate",
    "simulate_crossing",
    "__version__",
]
