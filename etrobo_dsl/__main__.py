try:
    from etrobo_dsl.cli.main import main
except KeyboardInterrupt:  # Ctrl-C while the package is still importing: no traceback
    import sys

    print("etrobo-dsl: interrupted", file=sys.stderr)
    raise SystemExit(130) from None

raise SystemExit(main())
