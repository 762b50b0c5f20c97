"""``python -m damper_report`` = the ``damper-report`` command."""

from damper_report.cli import main

main()
