"""Alembic environment: the store's schema changes, applied by JobStore.migrate() or `physanim migrate`."""

from alembic import context
from sqlalchemy import text

from physanim.jobs.store import Base, make_engine

# Several processes (an API and N workers) may start at once; on PostgreSQL one migrates at a time.
ADVISORY_LOCK = 7_170_002


def run_migrations_online() -> None:
    url = context.config.get_main_option("sqlalchemy.url")
    connection = context.config.attributes.get("connection")
    engine = None
    if connection is None:
        engine = make_engine(url)
        connection = engine.connect()
    try:
        postgres = connection.dialect.name == "postgresql"
        if postgres:
            connection.execute(text(f"SELECT pg_advisory_lock({ADVISORY_LOCK})"))
        context.configure(connection=connection, target_metadata=Base.metadata, render_as_batch=True)
        with context.begin_transaction():
            context.run_migrations()
        if postgres:
            connection.execute(text(f"SELECT pg_advisory_unlock({ADVISORY_LOCK})"))
            connection.commit()
    finally:
        if engine is not None:
            connection.close()
            engine.dispose()


run_migrations_online()
