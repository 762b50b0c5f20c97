"""Report output (PDF, Excel, plots). Shows results; never computes a verdict."""
