"""The REST API under ``/api``: thin routes in ``routes/``, shared dependencies in ``deps``."""
