/* Status codes: every code has its own message, and unknown codes are named so. */
#include "test_util.h"

#include "idra/status.h"

static void every_code_has_a_distinct_message(void **state) {
  (void)state;
  for (int a = IDRA_STATUS_MIN; a <= IDRA_OK; a++) {
    const char *ma = idra_strerror(a);
    assert_non_null(ma);
    assert_string_not_equal(ma, "unknown status");
    for (int b = a + 1; b <= IDRA_OK; b++) assert_string_not_equal(ma, idra_strerror(b));
  }
}

static void unknown_codes_are_reported_as_unknown(void **state) {
  (void)state;
  assert_string_equal(idra_strerror(1), "unknown status");
  assert_string_equal(idra_strerror(IDRA_STATUS_MIN - 1), "unknown status");
}

int main(void) {
  const struct CMUnitTest tests[] = {
    cmocka_unit_test(every_code_has_a_distinct_message),
    cmocka_unit_test(unknown_codes_are_reported_as_unknown),
  };
  return cmocka_run_group_tests_name("status_" IDRA_SCALAR_NAME, tests, NULL, NULL);
}
