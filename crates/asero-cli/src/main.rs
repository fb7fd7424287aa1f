//! `asero`: the command-line entry point of the asero toolkit (the library `asero_cli`
//! holds the commands; `asero_cli::main_entry` is the whole program).

fn main() -> std::process::ExitCode {
    asero_cli::main_entry()
}
