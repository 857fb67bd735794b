"""HTTP: the FastAPI app, thin routes, and the mapping from domain errors to HTTP."""
