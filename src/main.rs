//! The `diffdrive` binary: see `diffdrive --help`.

fn main() -> std::process::ExitCode {
    diffdrive::cli::main()
}
