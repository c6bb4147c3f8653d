# pinned from rosdistro 8468e88ccd523427f9131e39d2af0938f1c298b2
distributions:
  jazzy:
    distribution:
    - jazzy/distribution.yaml
    distribution_status: active
    distribution_type: ros2
    python_version: 3
type: index
version: 4
