# Prometheus scraping one branchguard fog gateway (deploy/compose.yml). Add a target per
# gateway; each becomes an `instance` in the dashboard's latency panel.
global:
  scrape_interval: 5s
scrape_configs:
  - job_name: branchguard-fog
    static_configs:
      - targets: ["fog:9100"]
