use super::*;

/// The CLI's exit codes tell apart what the user fixes (2), what the device or driver
/// failed (1) and what is a bug in miga (3), whose message says so.
#[test]
fn exit_codes_separate_user_device_and_internal_failures() {
    let user = Error::invalid("image.width", 0, "1 to 16384");
    assert_eq!(user.exit_code(), 2);
    let device = Error::Vulkan {
        call: "vkQueueSubmit",
        result: vk::Result::ERROR_DEVICE_LOST,
    };
    assert_eq!(device.exit_code(), 1);
    let bug = Error::Internal("buffer freed".into());
    assert_eq!(bug.exit_code(), 3);
    let text = bug.to_string();
    assert!(
        text.contains("buffer freed") && text.contains("bug in miga"),
        "{text}"
    );
}
