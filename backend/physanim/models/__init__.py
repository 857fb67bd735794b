"""Model schema (bodies, joints, actuators, contact points, display geometry) and built-ins."""

from physanim.models.geometry import Geometry
from physanim.models.library import UnknownModelError, list_models, load_model
from physanim.models.mjcf import to_mjcf
from physanim.models.schema import Actuator, Body, ContactPoint, GroundContact, Joint, Model

__all__ = [
    "Actuator",
    "Body",
    "ContactPoint",
    "Geometry",
    "GroundContact",
    "Joint",
    "Model",
    "UnknownModelError",
    "list_models",
    "load_model",
    "to_mjcf",
]
