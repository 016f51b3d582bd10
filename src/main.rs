fn main() -> std::process::ExitCode {
    mimic::cli::main()
}
