//! Validation: the debug messenger that counts errors, and object names and labels.

use ash::vk;
use std::ffi::{c_void, CStr, CString};
use std::sync::atomic::{AtomicU32, Ordering};
use std::sync::Mutex;

/// What the validation layers reported during a context's life.
#[derive(Debug, Default)]
pub struct DebugState {
    errors: AtomicU32,
    warnings: AtomicU32,
    messages: Mutex<Vec<String>>,
}

impl DebugState {
    /// Number of validation errors so far (including leaks reported at shutdown).
    pub fn errors(&self) -> u32 {
        self.errors.load(Ordering::SeqCst)
    }

    /// Number of validation warnings so far.
    pub fn warnings(&self) -> u32 {
        self.warnings.load(Ordering::SeqCst)
    }

    /// The error messages, for test failure output.
    pub fn messages(&self) -> Vec<String> {
        self.messages.lock().map(|m| m.clone()).unwrap_or_default()
    }

    /// Records an error found outside the layers (e.g. a leaked allocation at shutdown).
    pub fn record_error(&self, message: String) {
        self.errors.fetch_add(1, Ordering::SeqCst);
        eprintln!("miga: {message}");
        if let Ok(mut m) = self.messages.lock() {
            m.push(message);
        }
    }
}

/// The messenger's callback: counts errors and warnings and prints them on stderr.
///
/// # Safety
/// Called by the Vulkan loader with `user_data` pointing at the `DebugState` that the
/// messenger was created with, which outlives the messenger.
pub unsafe extern "system" fn callback(
    severity: vk::DebugUtilsMessageSeverityFlagsEXT,
    _kind: vk::DebugUtilsMessageTypeFlagsEXT,
    data: *const vk::DebugUtilsMessengerCallbackDataEXT<'_>,
    user_data: *mut c_void,
) -> vk::Bool32 {
    // SAFETY: see the function's contract; `data` is valid for the duration of the call.
    let (state, data) = unsafe { (&*(user_data as *const DebugState), &*data) };
    let message = if data.p_message.is_null() {
        String::from("(no message)")
    } else {
        // SAFETY: the loader passes a NUL-terminated string.
        unsafe { CStr::from_ptr(data.p_message) }
            .to_string_lossy()
            .into_owned()
    };
    if severity.contains(vk::DebugUtilsMessageSeverityFlagsEXT::ERROR) {
        state.record_error(format!("validation error: {message}"));
    } else if severity.contains(vk::DebugUtilsMessageSeverityFlagsEXT::WARNING) {
        state.warnings.fetch_add(1, Ordering::SeqCst);
        eprintln!("miga: validation warning: {message}");
    }
    vk::FALSE
}

/// Object naming and command-buffer labels, when VK_EXT_debug_utils is present.
pub struct Labels {
    loader: Option<ash::ext::debug_utils::Device>,
}

impl Labels {
    /// Wraps the device-level debug-utils functions, if the extension is enabled.
    pub fn new(loader: Option<ash::ext::debug_utils::Device>) -> Self {
        Labels { loader }
    }

    /// Sets the Vulkan object name so it shows in validation messages and RenderDoc.
    pub fn name<H: vk::Handle>(&self, handle: H, name: &str) {
        let Some(loader) = &self.loader else { return };
        let Ok(name) = CString::new(name) else { return };
        let info = vk::DebugUtilsObjectNameInfoEXT::default()
            .object_handle(handle)
            .object_name(&name);
        // SAFETY: the handle belongs to this device; naming failures are harmless.
        let _ = unsafe { loader.set_debug_utils_object_name(&info) };
    }

    /// Opens a labelled region in a command buffer.
    pub fn begin(&self, cmd: vk::CommandBuffer, label: &str) {
        let Some(loader) = &self.loader else { return };
        let Ok(label) = CString::new(label) else {
            return;
        };
        let info = vk::DebugUtilsLabelEXT::default().label_name(&label);
        // SAFETY: `cmd` is in the recording state.
        unsafe { loader.cmd_begin_debug_utils_label(cmd, &info) };
    }

    /// Closes the region opened by [`Labels::begin`].
    pub fn end(&self, cmd: vk::CommandBuffer) {
        if let Some(loader) = &self.loader {
            // SAFETY: `cmd` is recording and has an open label.
            unsafe { loader.cmd_end_debug_utils_label(cmd) };
        }
    }
}
