/* Physics of the joint FMU in C: the mirror of fmu_src/fmu/joint.py and the model core.
 *
 *   I th'' + B (th' - thb') + tau(th - thb) + G(th) = T_ext + T cos(w_f t + phi)
 *   thb = u_angle + X sin(w_b t),  thb' = u_velocity + X w_b cos(w_b t)
 *
 * The arithmetic follows the Python code operation for operation so that the two FMUs
 * agree to rounding; tests hold this file to the Python model to 1e-12.
 */
#ifndef CJ_MODEL_H
#define CJ_MODEL_H

#include <stddef.h>

typedef struct {
    double inertia, damping;
    int gravity_mode;         /* CJ_GRAVITY_OFF / EXACT / TAYLOR */
    double mgl;               /* m g l, the gravity torque scale */
    int torque_law;           /* CJ_LAW_POLYNOMIAL / CJ_LAW_CABLE */
    double poly_a, poly_y;
    double cable_N, cable_k, cable_F0;
    double l1, l3, pulley_offset; /* cable geometry: l1 = lambda l3, a = 4 lambda1 l3 */
    double length_at_zero;        /* cable length l(0) */
    double forcing_amplitude, forcing_frequency, forcing_phase;
    double base_amplitude, base_frequency;
    double internal_step;
} cj_params;

typedef struct {
    double torque, angle, velocity; /* held over a communication step */
} cj_inputs;

typedef struct {
    double theta, omega, alpha, joint_torque, input_power;
} cj_outputs;

/* Fill p from the parameter values indexed by value reference; on a bad parameter
 * return 0 and write the reason, naming the FMU variable, to msg. */
int cj_params_from_values(cj_params *p, const double *real, const int *integer, char *msg, size_t msg_size);

double cj_joint_torque_law(const cj_params *p, double delta);
void cj_rhs(const cj_params *p, const cj_inputs *u, double t, const double y[2], double dy[2]);
/* Number of equal RK4 steps no longer than p->internal_step that cover span (>= 1). */
double cj_rk4_step_count(const cj_params *p, double span);
/* Advance y from t0 to t1 in equal RK4 steps no longer than p->internal_step (rk4_advance). */
void cj_advance(const cj_params *p, const cj_inputs *u, double t0, double y[2], double t1);
void cj_compute_outputs(const cj_params *p, const cj_inputs *u, double t, const double y[2], cj_outputs *out);

#endif
