"""The rule engine: from identified modes and car-body signals to a maintenance verdict."""
