extends: minimal_vehicle.yaml
length: five
