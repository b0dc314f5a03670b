//! The state tables against the standard's own, transcribed as text in
//! `tests/standard/`, one row per function and one column per state, as
//! the standard prints them: what the code allows must be what they mark,
//! but for the choices stated here.

use fmu_export::{Call, Interface, Mode, Version};

/// A transcribed table: for each function, the states whose cell is marked.
struct Table {
    file: &'static str,
    rows: Vec<(String, Vec<String>)>,
}

impl Table {
    fn read(file: &'static str) -> Table {
        let path = format!("{}/tests/standard/{file}", env!("CARGO_MANIFEST_DIR"));
        let text = std::fs::read_to_string(&path).unwrap();
        let mut lines = text
            .lines()
            .filter(|l| !l.starts_with('#') && !l.trim().is_empty());
        let cells =
            |line: &str| -> Vec<String> { line.split('|').map(|c| c.trim().to_string()).collect() };
        let header = cells(lines.next().unwrap());
        let rows = lines
            .map(|line| {
                let row = cells(line);
                assert_eq!(row.len(), header.len(), "{file}: {line}");
                let marked = header[1..]
                    .iter()
                    .zip(&row[1..])
                    .filter(|(_, cell)| !cell.is_empty())
                    .map(|(state, _)| state.clone())
                    .collect();
                (row[0].clone(), marked)
            })
            .collect();
        Table { file, rows }
    }

    /// Whether the table marks `function` in `state`; a function it does
    /// not list fails the test.
    fn allows(&self, function: &str, state: &str) -> bool {
        let row = self.rows.iter().find(|(f, _)| f == function);
        let (_, marked) = row.unwrap_or_else(|| panic!("{} has no row {function}", self.file));
        marked.iter().any(|s| s == state)
    }
}

/// A state's column in the standard's tables.
fn column(version: Version, mode: Mode) -> &'static str {
    match (version, mode) {
        (_, Mode::Instantiated) => "instantiated",
        (_, Mode::Initialization) => "initializationMode",
        (Version::Fmi2, Mode::StepComplete) => "stepComplete",
        (Version::Fmi3, Mode::StepComplete) => "stepMode",
        (_, Mode::EventMode) => "eventMode",
        (_, Mode::ContinuousTimeMode) => "continuousTimeMode",
        (_, Mode::Terminated) => "terminated",
        (_, Mode::Error) => "error",
    }
}

const INTERFACES: [Interface; 2] = [Interface::CoSimulation, Interface::ModelExchange];

/// Compares `version`'s table in the code with the standard's, `narrower`
/// and `wider` where the code refuses or allows against it on purpose.
fn check(version: Version, narrower: &[(Call, Mode)], wider: &[(Call, Mode)]) {
    let tables = match version {
        Version::Fmi2 => [
            Table::read("fmi2-co-simulation.txt"),
            Table::read("fmi2-model-exchange.txt"),
        ],
        Version::Fmi3 => [Table::read("fmi3.txt"), Table::read("fmi3.txt")],
    };
    for (interface, table) in INTERFACES.into_iter().zip(&tables) {
        let calls = Call::ALL.into_iter().filter(|c| {
            let ours = c.interface().is_none_or(|i| i == interface);
            // FMI 2.0's own functions have no FMI 3.0 counterpart.
            ours && (version == Version::Fmi2 || c.fmi3_name() != c.name())
        });
        for call in calls {
            let name = match version {
                Version::Fmi2 => call.name(),
                Version::Fmi3 => call.fmi3_name(),
            };
            for mode in Mode::of(interface) {
                let standard = table.allows(name, column(version, mode));
                let expected = (standard && !narrower.contains(&(call, mode)))
                    || wider.contains(&(call, mode));
                assert_eq!(
                    call.allowed_in(version).contains(&mode),
                    expected,
                    "{name} in {interface:?} {mode:?}, against {}",
                    table.file
                );
            }
        }
    }
}

#[test]
fn the_fmi2_tables_are_the_standards_but_for_two_stated_choices() {
    // Refused where the standard allows: an instance in the error state
    // has no state worth saving.
    let narrower = [(Call::GetFMUstate, Mode::Error)];
    // Allowed where the standard does not say: after a step broke, the
    // master may ask for the last successful time (the step's start).
    let wider = [
        (Call::GetStatus, Mode::Error),
        (Call::GetRealStatus, Mode::Error),
        (Call::GetIntegerStatus, Mode::Error),
        (Call::GetBooleanStatus, Mode::Error),
        (Call::GetStringStatus, Mode::Error),
    ];
    check(Version::Fmi2, &narrower, &wider);
}

#[test]
fn the_fmi3_table_is_the_standards_but_for_one_stated_choice() {
    // As in FMI 2.0: an instance whose model failed has no state worth
    // saving.
    check(Version::Fmi3, &[(Call::GetFMUstate, Mode::Error)], &[]);
}
