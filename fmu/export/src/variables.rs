//! [`variables!`](crate::variables): a model's FMI variables declared once,
//! one row each, checked by the compiler.

/// Declares the variable table of a model: one row per FMI variable. A row
/// says the causality (`parameter`, `input`, `output`, `local`), the name
/// (an identifier, or a string such as `"der(x)"`), the value reference,
/// the keys of [`Variable`](crate::Variable)'s builder (`unit`, `min`,
/// `max`, `derivative` = the value reference of the state), the type
/// when it is not `f64` (`i32`, `bool`), and the model field it reads. Its
/// doc comment is the variable's description; its start value is what the
/// model's `Default` holds, read through the same getter.
///
/// A parameter or input writes back to the field it reads, unless the row
/// says how to set it (`, set(v) { ... }`). The block after `then` runs
/// after every set, for what depends on the variables (a cache, a road).
///
/// The compiler refuses two rows with the same value reference or name;
/// [`Table::new`](crate::Table::new) checks the rest (units declared,
/// ranges ordered, start values in range).
///
/// The macro implements [`Variables`](crate::Variables) for the model: the
/// table, and the check after every step that each Real output is finite,
/// its rows' tests written out in one branch.
///
/// ```
/// #[derive(Default)]
/// struct Spring { k: f64, x: f64, v: f64, held: bool, steps: i32 }
///
/// fmu_export::variables! {
///     static VARIABLES: [Spring] as s;
///
///     /// Stiffness
///     parameter k #0 (unit = "N/m", min = 0.0, max = 1e6) = s.k;
///     /// Whether the mass is held still
///     parameter held #1: bool = s.held, set(v) { s.held = v; s.x = 0.0 };
///     /// Position
///     output x #200 (unit = "m") = s.x;
///     /// Steps taken
///     output steps #201: i32 = s.steps;
///     /// Velocity
///     local "der(x)" #300 (unit = "m/s", derivative = 200) = s.v;
/// }
/// assert_eq!(VARIABLES[1].name, "held");
/// assert_eq!(VARIABLES[2].description, "Position");
/// assert_eq!(VARIABLES[4].derivative, Some(200));
/// ```
///
/// A value reference used twice does not compile:
///
/// ```compile_fail
/// #[derive(Default)]
/// struct Spring { k: f64, x: f64 }
///
/// fmu_export::variables! {
///     static VARIABLES: [Spring] as s;
///
///     /// Stiffness
///     parameter k #0 = s.k;
///     /// Position
///     output x #0 = s.x;
/// }
/// ```
///
/// Nor does a name used twice:
///
/// ```compile_fail
/// #[derive(Default)]
/// struct Spring { k: f64, x: f64 }
///
/// fmu_export::variables! {
///     static VARIABLES: [Spring] as s;
///
///     /// Stiffness
///     parameter k #0 = s.k;
///     /// Position
///     output k #1 = s.x;
/// }
/// ```
#[macro_export]
macro_rules! variables {
    (static $table:ident: [$model:ty] as $s:ident, then $after:block; $($rows:tt)*) => {
        $crate::variables!(@table $table, $model, $s, $after; $($rows)*);
    };
    (static $table:ident: [$model:ty] as $s:ident; $($rows:tt)*) => {
        $crate::variables!(@table $table, $model, $s, {}; $($rows)*);
    };
    (
        @table $table:ident, $model:ty, $s:ident, $after:block;
        $(
            $(#[doc = $doc:literal])+
            $causality:ident $name:tt #$vr:literal
            $(($($key:ident = $value:expr),* $(,)?))?
            $(: $ty:ident)?
            = $get:expr $(, set($v:ident) $set:block)?;
        )*
    ) => {
        static $table: &[$crate::Variable<$model>] = &[$(
            $crate::Variable::new(
                $crate::variables!(@name $name),
                $vr,
                $crate::variables!(@causality $causality),
                $crate::variables::description(concat!($($doc),+)),
                $crate::variables!(
                    @access $model, $s, $causality, [$($ty)?], $get,
                    [$($v $set)?], $after
                ),
            )
            $($(.$key($value))*)?
        ),*];
        const _: () = $crate::variables::assert_unique(
            &[$($vr),*],
            &[$($crate::variables!(@name $name)),*],
        );
        impl $crate::Variables for $model {
            fn variables() -> &'static [$crate::Variable<Self>] {
                $table
            }

            fn non_finite_output(&self) -> Option<(&'static str, f64)> {
                let $s = self;
                // The Real output rows' tests in one branch; only a failed
                // check walks the table to name the first.
                if true $(& $crate::variables!(@is_finite $causality [$($ty)?], $get))* {
                    return None;
                }
                $crate::variables::first_non_finite_output(self)
            }
        }
    };

    // Only a Real output can be non-finite.
    (@is_finite output [$(f64)?], $get:expr) => { f64::is_finite($get) };
    (@is_finite $causality:ident [$($ty:ident)?], $get:expr) => { true };

    (@name $name:ident) => { stringify!($name) };
    (@name $name:literal) => { $name };

    (@causality parameter) => { $crate::Causality::Parameter };
    (@causality input) => { $crate::Causality::Input };
    (@causality output) => { $crate::Causality::Output };
    (@causality local) => { $crate::Causality::Local };

    (@access $m:ty, $s:ident, output, [$($ty:ident)?], $get:expr, [], $after:block) => {
        $crate::variables!(@typed $m, $s, [$($ty)?], $get, None)
    };
    (@access $m:ty, $s:ident, local, [$($ty:ident)?], $get:expr, [], $after:block) => {
        $crate::variables!(@typed $m, $s, [$($ty)?], $get, None)
    };
    (@access $m:ty, $s:ident, $c:ident, [$($ty:ident)?], $get:expr, [], $after:block) => {
        $crate::variables!(
            @typed $m, $s, [$($ty)?], $get,
            Some(|$s: &mut $m, v| {
                $get = v;
                $after
            })
        )
    };
    (@access $m:ty, $s:ident, $c:ident, [$($ty:ident)?], $get:expr, [$v:ident $set:block], $after:block) => {
        $crate::variables!(
            @typed $m, $s, [$($ty)?], $get,
            Some(|$s: &mut $m, $v| {
                $set
                $after
            })
        )
    };

    (@typed $m:ty, $s:ident, [], $get:expr, $set:expr) => {
        $crate::Access::Real { get: |$s: &$m| $get, set: $set }
    };
    (@typed $m:ty, $s:ident, [f64], $get:expr, $set:expr) => {
        $crate::Access::Real { get: |$s: &$m| $get, set: $set }
    };
    (@typed $m:ty, $s:ident, [i32], $get:expr, $set:expr) => {
        $crate::Access::Integer { get: |$s: &$m| $get, set: $set }
    };
    (@typed $m:ty, $s:ident, [bool], $get:expr, $set:expr) => {
        $crate::Access::Boolean { get: |$s: &$m| $get, set: $set }
    };
}

/// The first output in table order that is not a finite number, with its
/// value, read through the table.
#[doc(hidden)]
pub fn first_non_finite_output<M: crate::Variables>(model: &M) -> Option<(&'static str, f64)> {
    M::variables()
        .iter()
        .filter(|v| v.causality == crate::Causality::Output)
        .map(|v| (v.name, v.get_f64(model)))
        .find(|(_, value)| !value.is_finite())
}

/// A doc comment as a description: its lines joined, the space that
/// follows `///` trimmed.
#[doc(hidden)]
pub const fn description(doc: &'static str) -> &'static str {
    doc.trim_ascii()
}

/// Fails the build when two rows share a value reference or a name.
#[doc(hidden)]
pub const fn assert_unique(vrs: &[u32], names: &[&str]) {
    let mut i = 0;
    while i < vrs.len() {
        let mut j = i + 1;
        while j < vrs.len() {
            assert!(
                vrs[i] != vrs[j],
                "two variables have the same value reference"
            );
            assert!(
                !same(names[i], names[j]),
                "two variables have the same name"
            );
            j += 1;
        }
        i += 1;
    }
}

const fn same(a: &str, b: &str) -> bool {
    let (a, b) = (a.as_bytes(), b.as_bytes());
    if a.len() != b.len() {
        return false;
    }
    let mut i = 0;
    while i < a.len() {
        if a[i] != b[i] {
            return false;
        }
        i += 1;
    }
    true
}
