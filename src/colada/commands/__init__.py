"""One module per `colada` subcommand: `add_parser(subparsers)` and the function it runs."""
