from foldenv.cli.main import main

raise SystemExit(main())
