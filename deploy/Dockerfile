# The fog of deploy/compose.yml: this checkout, its pinned dependencies, a C compiler for the
# native backend.
FROM python:3.11-slim
RUN apt-get update && apt-get install -y --no-install-recommends gcc libc6-dev libgomp1 \
    && rm -rf /var/lib/apt/lists/*
WORKDIR /branchguard
COPY . .
RUN pip install --no-cache-dir -c constraints.txt .
EXPOSE 7000 9100
