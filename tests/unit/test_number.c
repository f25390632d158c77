/* slew_number_parse: the one number grammar of system files and options. */
#include <float.h>
#include <math.h>

#include "slew_io.h"
#include "test_util.h"

static void accepted(void **state)
{
    (void)state;
    static const struct {
        const char *text;
        double value;
    } ok[] = {{"1", 1},          {"-2.5", -2.5},   {"+3", 3},
              {".5", 0.5},       {"3.", 3},        {"1e-3", 1e-3},
              {"2E+2", 200},     {"007", 7},       {"-0", 0},
              {"1.7976931348623157e308", DBL_MAX}, {"1e-400", 0}};
    for (size_t i = 0; i < sizeof ok / sizeof ok[0]; i++) {
        double v = NAN;
        assert_int_equal(slew_number_parse(ok[i].text, &v), SLEW_OK);
        assert_true(v == ok[i].value);
        assert_false(signbit(v) && v == 0); /* "-0" is +0 */
    }
    double tiny = 0;
    assert_int_equal(slew_number_parse("5e-320", &tiny), SLEW_OK);
    assert_true(tiny > 0 && tiny < DBL_MIN); /* an underflow stays a value */
}

static void refused(void **state)
{
    (void)state;
    static const char *bad[] = {"",     " 5",   "5 ",   "0x10", "inf",
                                "-inf", "nan",  "NAN",  "infinity",
                                "1e",   "1e+",  "+",    "-",    ".",
                                "e5",   "5x",   "1,5",  "1.2.3", "--1",
                                "1e5.", "\t1",  "1_000"};
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        double v = 42;
        assert_int_equal(slew_number_parse(bad[i], &v), SLEW_ERR_PARSE);
        assert_true(v == 42); /* untouched */
    }
    double v = 42;
    assert_int_equal(slew_number_parse("1e999", &v), SLEW_ERR_RANGE);
    assert_int_equal(slew_number_parse("-1e999", &v), SLEW_ERR_RANGE);
    assert_true(v == 42);
    assert_int_equal(slew_number_parse(NULL, &v), SLEW_ERR_ARG);
    assert_int_equal(slew_number_parse("1", NULL), SLEW_ERR_ARG);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(accepted),
        cmocka_unit_test(refused),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
