"""physanim: control of physically-based animation as a web service and a browser studio."""

__version__ = "0.1.0"
