/*
 * Motor efficiency maps: efficiency over a torque x speed grid, read from a CSV file
 * whose header row holds the speeds (rpm) and whose rows start with a torque (N m).
 * Evaluated by bilinear interpolation (thesis Sec. 2.1.1, "motor efficiency map").
 */
#ifndef EV_MOTORMAP_H
#define EV_MOTORMAP_H

#include <stddef.h>

#include "err.h"

struct ev_motor_map {
	size_t nt, nw;		/* torque rows, speed columns */
	double *tau;		/* N m, increasing */
	double *omega;		/* rad/s, increasing */
	double *eta;		/* eta[i * nw + j] at tau[i], omega[j], in (0, 1] */
};

/*
 * Parses a map: header "torque_Nm,SPEED1,SPEED2,..." (speeds in rpm), then rows
 * "TORQUE,eta,eta,...". Efficiencies are fractions in (0, 1]; torques and speeds
 * must increase strictly. name is used in messages.
 */
int ev_motor_map_parse(const char *text, size_t len, const char *name,
    struct ev_motor_map *m, struct ev_err *err);
int ev_motor_map_load(const char *path, struct ev_motor_map *m, struct ev_err *err);
void ev_motor_map_free(struct ev_motor_map *m);

/*
 * Bilinear efficiency at |tau| (N m) and |omega| (rad/s). Returns 0, or -1 with
 * the reason in err when the point lies outside the table; then *eta is the value
 * at the nearest edge of the table, so a caller that counts the case can go on.
 */
int ev_motor_map_eval(const struct ev_motor_map *m, double tau, double omega,
    double *eta, struct ev_err *err);

#endif
