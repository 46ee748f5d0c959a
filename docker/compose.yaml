# api + workers + Redis + PostgreSQL. Run from the repository root:
#   docker compose -f docker/compose.yaml up --build --scale worker=2
x-env: &env
  SPINAXIS_DATABASE_URL: postgresql+psycopg://spinaxis:spinaxis@postgres:5432/spinaxis
  SPINAXIS_QUEUE: dramatiq
  SPINAXIS_REDIS_URL: redis://redis:6379/0

services:
  postgres:
    image: postgres:15
    environment:
      POSTGRES_USER: spinaxis
      POSTGRES_PASSWORD: spinaxis
      POSTGRES_DB: spinaxis
    volumes: [pgdata:/var/lib/postgresql/data]
    healthcheck:
      test: ["CMD", "pg_isready", "-U", "spinaxis"]
      interval: 2s
      retries: 30

  redis:
    image: redis:7
    healthcheck:
      test: ["CMD", "redis-cli", "ping"]
      interval: 2s
      retries: 30

  # The API listens beyond loopback, so it needs keys: the first `up` makes an admin key and prints
  # it once (`docker compose -f docker/compose.yaml logs keys`); later starts make none.
  keys:
    build: {context: .., dockerfile: docker/Dockerfile}
    environment: *env
    command: ["spinaxis", "keys", "create", "--name", "admin", "--admin", "--if-none"]
    depends_on:
      postgres: {condition: service_healthy}
    restart: "no"

  api:
    build: {context: .., dockerfile: docker/Dockerfile}
    environment: *env
    command: ["spinaxis", "serve", "--host", "0.0.0.0", "--port", "8000", "--workers", "0"]
    ports: ["8000:8000"]
    restart: unless-stopped
    depends_on:
      postgres: {condition: service_healthy}
      redis: {condition: service_healthy}
      keys: {condition: service_completed_successfully}

  worker:
    build: {context: .., dockerfile: docker/Dockerfile}
    environment: *env
    # One process per CPU of the container, one thread each (CPU-bound runs). When one process
    # dies (an out-of-memory kill), Dramatiq stops the others and the container exits: restarted
    # here. Their runs are not lost: those stopped are re-queued, the killed one's lease expires.
    command: ["spinaxis", "worker", "--processes", "2", "--threads", "1"]
    restart: unless-stopped
    depends_on:
      postgres: {condition: service_healthy}
      redis: {condition: service_healthy}
      api: {condition: service_started}
    stop_grace_period: 30s

volumes:
  pgdata:
