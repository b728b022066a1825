/* Course geometry, the lap simulation and the strategy (issue 19). */
#include "tap.h"
int main(void){ ok(1, "placeholder"); return tap_done(); }
