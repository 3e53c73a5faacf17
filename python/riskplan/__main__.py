from riskplan.cli import main

raise SystemExit(main())
