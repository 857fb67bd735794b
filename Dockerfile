# physanim image: the API (`physanim serve`) and the workers (`physanim worker`), run as a user without root.
FROM python:3.11-slim
RUN apt-get update && apt-get install -y --no-install-recommends gcc nodejs npm && rm -rf /var/lib/apt/lists/*
RUN useradd --create-home --uid 10001 physanim && mkdir -p /data /home/physanim/.cache/physanim \
    && chown -R physanim /data /home/physanim/.cache
WORKDIR /app
COPY pyproject.toml README.md ./
COPY backend ./backend
RUN pip install --no-cache-dir .
COPY frontend/package.json frontend/package-lock.json ./frontend/
RUN cd frontend && npm ci --no-audit --no-fund
COPY frontend ./frontend
ENV PHYSANIM_DATA_DIR=/data PHYSANIM_FRONTEND_DIR=/app/frontend
USER physanim
EXPOSE 8000
CMD ["physanim", "serve", "--host", "0.0.0.0", "--port", "8000"]
