//! The `dweet` binary: the command line over the `dweet` library. Its module tree (`cli/`)
//! owns flags, printing, progress bars, plots and exit codes; the library only returns
//! results, errors and events.

mod cli;

fn main() -> std::process::ExitCode {
    cli::main()
}
