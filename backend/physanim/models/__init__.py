"""Model schema (bodies, joints, actuators, contact points, display geometry) and built-ins."""
