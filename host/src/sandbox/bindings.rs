//! Host bindings generated from wit/, in one place. Imports are trappable so that the
//! host can stop a run (the call cap) from inside a robot call.

wasmtime::component::bindgen!({
    world: "python-interpreter",
    path: "../wit",
    imports: { default: trappable },
});
