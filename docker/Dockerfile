# The spinaxis image: the same image runs the API (`spinaxis serve`) and the workers (`spinaxis worker`).
FROM python:3.11-slim

ENV PYTHONDONTWRITEBYTECODE=1 \
    PYTHONUNBUFFERED=1 \
    PIP_NO_CACHE_DIR=1 \
    NUMBA_CACHE_DIR=/var/cache/numba \
    OPENBLAS_NUM_THREADS=1 \
    OMP_NUM_THREADS=1 \
    MKL_NUM_THREADS=1

WORKDIR /app
COPY pyproject.toml README.md ./
COPY engine ./engine
COPY schemas ./schemas
COPY service ./service
COPY migrations ./migrations
# setup.py ships the SDK inside the package as service.cli.sdk (spinaxis sweep uses it).
COPY setup.py ./
COPY client/spinaxis_client ./client/spinaxis_client
RUN pip install . "psycopg[binary]>=3.1" "dramatiq[redis]>=1.16" \
    && mkdir -p /var/cache/numba \
    && useradd --create-home --uid 10001 spinaxis \
    && chown spinaxis /var/cache/numba

USER spinaxis
# Compile the engine once into the numba cache at build time (workers then only load it). Not from
# /app: there `python -c` would import the source copy, and numba keys its cache by the source
# file's path, so the installed copy that `spinaxis` runs would miss it and compile at every start.
WORKDIR /home/spinaxis
RUN python -c "from service.jobs.pool import warm_up; warm_up()"

EXPOSE 8000
CMD ["spinaxis", "serve", "--host", "0.0.0.0", "--port", "8000", "--workers", "0"]
