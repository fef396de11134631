# cranksim: the web app and REST API in one container.
#   docker build -t cranksim .
#   docker run -p 8000:8000 -v cranksim-data:/data cranksim
# Settings come from CRANKSIM_* environment variables (see backend/core/config.py). The design page is
# package data of the install (the frontend package), so no path to it is configured here.
FROM python:3.11-slim

ENV PYTHONDONTWRITEBYTECODE=1 \
    PYTHONUNBUFFERED=1 \
    PIP_NO_CACHE_DIR=1 \
    PIP_DISABLE_PIP_VERSION_CHECK=1 \
    CRANKSIM_DATA_DIR=/data

WORKDIR /app
COPY . /app
# The MBS run compiles the numba kernels into the package's cache, so the first job starts fast.
RUN pip install -c constraints.txt '/app[fast]' \
    && cranksim preset thesis-2cyl-gas > /tmp/warm.json \
    && cranksim run /tmp/warm.json --model mbs -o steps_per_rev=50 -o settle_cycles=0 > /dev/null \
    && rm /tmp/warm.json \
    && useradd --create-home --uid 10001 --shell /usr/sbin/nologin cranksim \
    && mkdir -p /data \
    && chown cranksim:cranksim /data

USER cranksim
VOLUME ["/data"]
EXPOSE 8000
HEALTHCHECK --interval=30s --timeout=5s --start-period=20s --retries=3 \
    CMD ["python", "-c", "import sys, urllib.request; sys.exit(0 if urllib.request.urlopen('http://127.0.0.1:8000/api/health', timeout=4).status == 200 else 1)"]
CMD ["cranksim", "serve", "--host", "0.0.0.0", "--port", "8000"]
