from etrobo_dsl.cli.main import main

raise SystemExit(main())
