# make serve runs Voila here: a class's server, with the settings of gearlab.serving.settings
from gearlab.serving.settings import configure

configure(get_config(), "serve")  # noqa: F821 (traitlets gives a config file get_config)
