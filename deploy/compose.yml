# A fog with Prometheus and Grafana (docs/fleet.md, "Dashboard"). An example, not needed by
# the tests:
#
#   docker compose -f deploy/compose.yml up
#   # Grafana on http://127.0.0.1:3000 (admin / admin), dashboard "branchguard fog";
#   # edges connect to 127.0.0.1:7000
#
# The fog image is built from this checkout (deploy/Dockerfile).
services:
  fog:
    build:
      context: ..
      dockerfile: deploy/Dockerfile
    command: ["branchguard", "fog", "serve", "--model", "models/mbv2-8.bgm", "--host", "0.0.0.0",
              "--port", "7000", "--metrics-port", "9100", "--metrics-host", "0.0.0.0"]
    ports: ["127.0.0.1:7000:7000"]
  prometheus:
    image: prom/prometheus:v3.5.0
    volumes: ["./prometheus/prometheus.yml:/etc/prometheus/prometheus.yml:ro"]
    ports: ["127.0.0.1:9090:9090"]
  grafana:
    image: grafana/grafana-oss:12.1.0
    environment:
      GF_SECURITY_ADMIN_PASSWORD: admin
      GF_DASHBOARDS_DEFAULT_HOME_DASHBOARD_PATH: /var/lib/grafana/dashboards/branchguard-fog.json
    volumes:
      - ./grafana/provisioning:/etc/grafana/provisioning:ro
      - ./grafana/dashboards:/var/lib/grafana/dashboards:ro
    ports: ["127.0.0.1:3000:3000"]
