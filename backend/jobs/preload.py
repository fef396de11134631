"""Imported first by the forkserver, and only there (``runner.PRELOAD``): the forkserver dies with the server.

Before the heavy imports of ``backend.jobs.worker``, so that a server killed during them leaves nothing.
"""

from backend.jobs.lifeline import guard_forkserver

guard_forkserver()
