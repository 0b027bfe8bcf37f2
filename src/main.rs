//! The `posespace` binary: the editor and the command line (see [`posespace::cli`]).

fn main() -> std::process::ExitCode {
    posespace::cli::main()
}
