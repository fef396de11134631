"""The cranksim web app: REST job API (FastAPI), job store and workers, CLI and exports.

==================  ==========================================================================
module              job
==================  ==========================================================================
``main``            ``create_app()``: the FastAPI app, its lifespan, CORS, body limit, frontend
``core``            settings (``CRANKSIM_*``) and the one error shape
``api``             routes under ``/api`` and their dependencies
``schemas``         pydantic models at the edge (description, jobs, errors, small answers)
``jobs``            SQLite job store, dispatcher and worker processes, limits, content hash
``derived``         derived quantities of ``POST /api/validate``
``cli``             the ``cranksim`` command
``export``          result series as CSV
==================  ==========================================================================
"""

from importlib.metadata import PackageNotFoundError, version

try:
    __version__ = version("cranksim")
except PackageNotFoundError:  # running from a source tree that is not installed
    __version__ = "0.0.0+source"
