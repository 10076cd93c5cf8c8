//! The GPU ABI shared with the shaders, from its one definition in `shaders/abi.rs`: the
//! members of the `Params` block, the specialization constants and every pass's bindings
//! (included here as they are), and what build.rs generated from them: the `#[repr(C)]`
//! [`GpuParams`], its member offsets and the specialization-constant ids ([`spec_id`]).
//! The shaders include the GLSL generated from the same tables.

include!(concat!(env!("CARGO_MANIFEST_DIR"), "/shaders/abi.rs"));
include!(concat!(env!("OUT_DIR"), "/gpu_params.rs"));

impl GpuParams {
    /// The block's bytes as the shader reads them.
    pub fn as_bytes(&self) -> &[u8] {
        bytemuck::bytes_of(self)
    }
}

#[cfg(test)]
mod tests;
