from plant_sim.cli import main

raise SystemExit(main())
