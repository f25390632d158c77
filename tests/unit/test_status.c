/* Status codes have text, and unknown codes do not crash. */
#include <string.h>

#include "slew.h"
#include "test_util.h"

static void every_status_has_text(void **state)
{
    (void)state;
#define CHECK_(name, value, text) \
    assert_string_equal(slew_status_str(name), text);
    SLEW_STATUS_LIST(CHECK_)
#undef CHECK_
    assert_string_equal(slew_status_str((slew_status)12345), "unknown status");
}

int main(void)
{
    const struct CMUnitTest tests[] = {cmocka_unit_test(every_status_has_text)};
    return cmocka_run_group_tests(tests, NULL, NULL);
}
