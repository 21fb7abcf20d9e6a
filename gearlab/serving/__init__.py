"""What runs inside a Jupyter or Voila server for gearlab: its settings (:mod:`.settings`, written
once), and the server-side classes they name. Importing it loads no Jupyter internals and nothing
of a kernel's; each module is imported where it is named."""
