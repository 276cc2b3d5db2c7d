"""A scene's method options checked before anything runs: :func:`check_method_options` builds
the method on the scene's column, so that its own checks of the option values (the methods'
``check_options``: tol, dt, pulse_steps, the moving window's settings, ...) run at the
workflow's start, and turns what they refuse into a ConfigError naming the config key. The
schema and ``check_option_names`` see only the options' names."""

from granular_column.errors import ConfigError


def check_method_options(method, column, options, where):
    """Build ``method`` (a key of ``granular_column.METHODS``) on ``column`` with ``options``;
    ConfigError naming ``where`` (the options' config key) and the value it refuses."""
    from granular_column.solvers import METHODS

    if not isinstance(options, dict):
        raise ConfigError(f"{where}={options!r} must map option names to values")
    try:
        METHODS[method](column, **options)
    except ConfigError as error:
        raise ConfigError(f"{where}: {error}") from None
    except (TypeError, ValueError) as error:  # the methods' own checks of the values
        raise ConfigError(f"{where}={options!r}: method {method!r} refuses them: {error}") from None
