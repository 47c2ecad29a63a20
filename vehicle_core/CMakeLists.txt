# vehicle_core: filled in by its part
