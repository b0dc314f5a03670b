//! The parameter and return types of a C function, read off the standard's
//! header type for it (`fmi2GetRealTYPE`: an `Option` of the function
//! pointer). The exported functions take their signatures from here, so
//! that the only signature written by hand is the generic function's, and
//! the compiler holds it to the header's when the one calls the other.

/// The type of parameter `I`.
#[doc(hidden)]
pub trait Param<const I: usize> {
    type T;
}

/// The return type.
#[doc(hidden)]
pub trait Returns {
    type T;
}

macro_rules! signature {
    ($($a:ident $i:tt),*) => {
        impl<R, $($a),*> Returns for Option<unsafe extern "C" fn($($a),*) -> R> {
            type T = R;
        }
        signature!(@params [$($a),*] $($a $i),*);
    };
    (@params $all:tt $($a:ident $i:tt),*) => {
        $(signature!(@param $all $a $i);)*
    };
    (@param [$($all:ident),*] $a:ident $i:tt) => {
        impl<R, $($all),*> Param<$i> for Option<unsafe extern "C" fn($($all),*) -> R> {
            type T = $a;
        }
    };
}

// Up to the twelve parameters of fmi3InstantiateCoSimulation.
signature!();
signature!(A0 0);
signature!(A0 0, A1 1);
signature!(A0 0, A1 1, A2 2);
signature!(A0 0, A1 1, A2 2, A3 3);
signature!(A0 0, A1 1, A2 2, A3 3, A4 4);
signature!(A0 0, A1 1, A2 2, A3 3, A4 4, A5 5);
signature!(A0 0, A1 1, A2 2, A3 3, A4 4, A5 5, A6 6);
signature!(A0 0, A1 1, A2 2, A3 3, A4 4, A5 5, A6 6, A7 7);
signature!(A0 0, A1 1, A2 2, A3 3, A4 4, A5 5, A6 6, A7 7, A8 8);
signature!(A0 0, A1 1, A2 2, A3 3, A4 4, A5 5, A6 6, A7 7, A8 8, A9 9);
signature!(A0 0, A1 1, A2 2, A3 3, A4 4, A5 5, A6 6, A7 7, A8 8, A9 9, A10 10);
signature!(A0 0, A1 1, A2 2, A3 3, A4 4, A5 5, A6 6, A7 7, A8 8, A9 9, A10 10, A11 11);

/// Exports C function `$name` of the standard's header type `$header`,
/// with parameters named `$arg`, as a call of the generic function of that
/// name in `$module` on `$model`.
#[doc(hidden)]
#[macro_export]
macro_rules! __export_function {
    (@typed $module:tt, $model:ty, $name:ident, $header:ident, $args:tt, [$($typed:tt)*],
        [$next:ident $($rest:ident)*], [$i:tt $($is:tt)*]) => {
        $crate::__export_function!(@typed $module, $model, $name, $header, $args,
            [$($typed)* $next: <$header as $crate::Param<$i>>::T,], [$($rest)*], [$($is)*]);
    };
    (@typed [$($module:tt)*], $model:ty, $name:ident, $header:ident, [$($arg:ident)*],
        [$($typed:tt)*], [], $unused:tt) => {
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn $name($($typed)*) -> <$header as $crate::Returns>::T {
            // SAFETY: the importer keeps the standard's contract of this
            // function, which is the contract of the one it calls.
            unsafe { $($module)*::$name::<$model>($($arg),*) }
        }
    };
    ($module:tt, $model:ty, $name:ident, $header:ident, [$($arg:ident)*]) => {
        $crate::__export_function!(@typed $module, $model, $name, $header, [$($arg)*], [],
            [$($arg)*], [0 1 2 3 4 5 6 7 8 9 10 11]);
    };
}
