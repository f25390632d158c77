#include "slew.h"

const char *slew_status_str(slew_status status)
{
    switch (status) {
#define SLEW_STATUS_CASE_(name, value, text) \
    case name:                               \
        return text;
        SLEW_STATUS_LIST(SLEW_STATUS_CASE_)
#undef SLEW_STATUS_CASE_
    }
    return "unknown status";
}
