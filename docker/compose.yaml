# One replica on SQLite (the default):
#   docker compose -f docker/compose.yaml up --build
# Two replicas sharing one PostgreSQL (http://127.0.0.1:8081 and :8082; put a load balancer in
# front for one address). Set POSTGRES_PASSWORD for anything but a local trial:
#   docker compose -f docker/compose.yaml --profile replicas up --build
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

  postgres:
    profiles: [replicas]
    image: postgres:15-bookworm
    environment:
      POSTGRES_USER: jampacker
      POSTGRES_PASSWORD: ${POSTGRES_PASSWORD:-jampacker}
      POSTGRES_DB: jampacker
    volumes:
      - postgres-data:/var/lib/postgresql/data
    healthcheck:
      test: ["CMD", "pg_isready", "-U", "jampacker", "-d", "jampacker"]
      interval: 2s
      timeout: 3s
      retries: 30
    restart: unless-stopped

  replica-1: &replica
    profiles: [replicas]
    image: jampacker:latest
    build:
      context: ..
      dockerfile: docker/Dockerfile
    # The tables are created (and migrated) by whichever replica starts first.
    command: ["jampacker", "serve", "--host", "0.0.0.0", "--port", "8080", "--store", "postgres",
              "--db", "postgresql://jampacker:${POSTGRES_PASSWORD:-jampacker}@postgres:5432/jampacker"]
    depends_on:
      postgres:
        condition: service_healthy
    ports:
      - "127.0.0.1:8081:8080"
    restart: unless-stopped
    stop_grace_period: 15s

  replica-2:
    <<: *replica
    ports:
      - "127.0.0.1:8082:8080"

volumes:
  jampacker-data:
  postgres-data:
