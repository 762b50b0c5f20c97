"""Linear time-invariant simulation and the vertical vehicle model of the virtual test."""
