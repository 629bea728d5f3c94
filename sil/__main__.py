from sil.cli import main

raise SystemExit(main())
