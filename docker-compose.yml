# physanim deployment: the API, RQ workers (scale them: `docker compose up --scale worker=4`),
# Redis for the queue, PostgreSQL for jobs and results. Secrets come from the environment (or an
# .env file beside this one), never from this file: POSTGRES_PASSWORD, REDIS_PASSWORD and
# PHYSANIM_ADMIN_KEY (the first API key, owner 'admin'; create the others with
# `docker compose exec api physanim keys create --owner NAME`). API keys are required.
x-physanim-env: &physanim-env
  PHYSANIM_ENGINE: rq
  PHYSANIM_REDIS_URL: redis://:${REDIS_PASSWORD:?set REDIS_PASSWORD}@redis:6379/0
  PHYSANIM_DATABASE_URL: postgresql+psycopg://physanim:${POSTGRES_PASSWORD:?set POSTGRES_PASSWORD}@postgres:5432/physanim
  PHYSANIM_REQUIRE_KEYS: "1"
  PHYSANIM_ADMIN_KEY: ${PHYSANIM_ADMIN_KEY:?set PHYSANIM_ADMIN_KEY (16 characters or more)}

services:
  api:
    build: .
    image: physanim:0.1.0
    command: ["physanim", "serve", "--host", "0.0.0.0", "--port", "8000"]
    ports:
      - "127.0.0.1:8000:8000"
    environment: *physanim-env
    volumes:
      - compiled-functions:/home/physanim/.cache/physanim  # gcc's output, kept across restarts
    depends_on:
      redis:
        condition: service_healthy
      postgres:
        condition: service_healthy
    healthcheck:
      test: ["CMD", "python", "-c", "import urllib.request; urllib.request.urlopen('http://127.0.0.1:8000/api/health')"]
      interval: 10s
      timeout: 3s
      retries: 5
    restart: unless-stopped

  worker:
    image: physanim:0.1.0
    command: ["physanim", "worker"]
    environment: *physanim-env
    volumes:
      - compiled-functions:/home/physanim/.cache/physanim
    depends_on:
      api:
        condition: service_healthy  # the API applies the store's migrations at start-up
      redis:
        condition: service_healthy
    healthcheck:
      test: ["CMD", "physanim", "worker", "--check"]  # this container's worker heartbeats on the queue
      interval: 10s
      timeout: 3s
      retries: 5
    restart: unless-stopped

  worker-interactive:  # takes interactive jobs only: a short job starts while the workers above run long ones
    image: physanim:0.1.0
    command: ["physanim", "worker", "--interactive-only"]
    environment: *physanim-env
    volumes:
      - compiled-functions:/home/physanim/.cache/physanim
    depends_on:
      api:
        condition: service_healthy
      redis:
        condition: service_healthy
    healthcheck:
      test: ["CMD", "physanim", "worker", "--check"]
      interval: 10s
      timeout: 3s
      retries: 5
    restart: unless-stopped

  redis:
    image: redis:7.0
    command: ["redis-server", "--appendonly", "yes", "--requirepass", "${REDIS_PASSWORD:?set REDIS_PASSWORD}"]
    volumes:
      - redis-data:/data
    environment:
      REDISCLI_AUTH: ${REDIS_PASSWORD:?set REDIS_PASSWORD}
    healthcheck:
      test: ["CMD", "redis-cli", "ping"]
      interval: 5s
      timeout: 3s
      retries: 10

  postgres:
    image: postgres:15
    environment:
      POSTGRES_USER: physanim
      POSTGRES_PASSWORD: ${POSTGRES_PASSWORD:?set POSTGRES_PASSWORD}
      POSTGRES_DB: physanim
    volumes:
      - postgres-data:/var/lib/postgresql/data
    healthcheck:
      test: ["CMD-SHELL", "pg_isready -U physanim -d physanim"]
      interval: 5s
      timeout: 3s
      retries: 10

volumes:
  redis-data:
  postgres-data:
  compiled-functions:
