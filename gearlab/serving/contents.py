"""The files a student's server shows: read-only. A server-side module for the hub's single-user
servers (``deploy/jupyterhub_config.py`` names it): with the local spawner every student's server
runs in the repository as the hub's user, and jupyter-server's contents API would otherwise let a
logged-in student change the lessons, the apps or gearlab itself for everyone."""

from __future__ import annotations

from jupyter_server.services.contents.largefilemanager import AsyncLargeFileManager
from tornado.web import HTTPError

__all__ = ["ReadOnlyContents"]

_REFUSED = "this server's files are read-only: the course is the same for every student"


class ReadOnlyContents(AsyncLargeFileManager):
    """jupyter-server's file contents, with every write refused (403): saving, creating, copying,
    renaming and deleting files, and checkpoints. Reading (what Voila renders) is as before."""

    async def save(self, model, path=""):
        """Refused."""
        raise HTTPError(403, _REFUSED)

    async def delete_file(self, path):
        """Refused."""
        raise HTTPError(403, _REFUSED)

    async def rename_file(self, old_path, new_path):
        """Refused."""
        raise HTTPError(403, _REFUSED)

    async def create_checkpoint(self, path):
        """Refused."""
        raise HTTPError(403, _REFUSED)

    async def restore_checkpoint(self, checkpoint_id, path):
        """Refused."""
        raise HTTPError(403, _REFUSED)

    async def delete_checkpoint(self, checkpoint_id, path):
        """Refused."""
        raise HTTPError(403, _REFUSED)
