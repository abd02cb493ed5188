# Grafana provisioning: load the dashboards in /var/lib/grafana/dashboards (deploy/compose.yml
# mounts deploy/grafana/dashboards there).
apiVersion: 1
providers:
  - name: branchguard
    folder: branchguard
    type: file
    options:
      path: /var/lib/grafana/dashboards
