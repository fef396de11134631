"""Settings and the error shape shared by every route."""
