/* Unit tests of the gnuplot script writers (no gnuplot needed). */
#include "plotscript.h"
#include "tap.h"

int
main(void)
{
	return tap_done();
}
