# physanim deployment. Today: the API with the embedded engine and its SQLite store on a volume.
# Workers (RQ over Redis) and PostgreSQL join with the distributed-workers work.
name: physanim
services:
  api:
    build: .
    image: physanim:0.1.0
    ports:
      - "127.0.0.1:8000:8000"
    environment:
      PHYSANIM_ENGINE: embedded
      PHYSANIM_DATA_DIR: /data
    volumes:
      - physanim-data:/data
    healthcheck:
      test: ["CMD", "python", "-c", "import urllib.request; urllib.request.urlopen('http://127.0.0.1:8000/api/health')"]
      interval: 10s
      timeout: 3s
      retries: 5
    restart: unless-stopped
volumes:
  physanim-data:
