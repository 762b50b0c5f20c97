"""damper-report: technical state of railway secondary vertical dampers from in-service
vertical accelerations, by operational modal analysis (OMA-LSCE) and regression rules."""

__version__ = "0.7.0"
