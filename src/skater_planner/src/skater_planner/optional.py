"""The planner's optional dependencies, imported where a method needs them."""


def casadi_for(method, error):
    """casadi, or `error` naming `method` and how to install it (a method's own exception type)."""
    try:
        import casadi
    except ImportError as e:  # pragma: no cover - installed by scripts/pydeps.sh
        raise error(
            f"method {method} needs casadi (scripts/pydeps.sh installs the pinned wheel into .deps/python): {e}"
        ) from None
    return casadi
