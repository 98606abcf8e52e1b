# docker compose -f docker/compose.yaml up --build
services:
  jampacker:
    build:
      context: ..
      dockerfile: docker/Dockerfile
    image: jampacker:latest
    ports:
      - "127.0.0.1:8080:8080"
    volumes:
      - jampacker-data:/data
    restart: unless-stopped
    # Longer than the server's --grace-ms (10 s), so running jobs can finish or be requeued.
    stop_grace_period: 15s

volumes:
  jampacker-data:
