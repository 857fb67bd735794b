"""Jobs: the store (SQLAlchemy), the engines that run jobs, and the code a job process runs."""
