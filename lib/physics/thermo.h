/* Ideal-gas properties of the cylinder and manifold gas.
 *
 * The gas is air plus the products of the fuel burned in it, characterised
 * by the burned-fuel/air mass ratio F (equivalence ratio phi = F/F_s).
 * Below DS_THERMO_T_FROZEN the mixture is frozen (no dissociation): N2, O2,
 * CO2, H2O (and CO, H2 for phi > 1, water-gas equilibrium), from NASA
 * 7-coefficient polynomials.  Above it, optionally, the products are in
 * chemical equilibrium with dissociation (Olikara & Borman 1975 species
 * set), applied as a tabulated correction to the frozen properties (table
 * generated at build time by gen_dissociation_table.c from the same NASA
 * data).  All values are per unit mass, SI, absolute enthalpies including
 * formation enthalpy at 298.15 K.  docs/physics/thermo.md.
 */
#ifndef DS_PHYSICS_THERMO_H
#define DS_PHYSICS_THERMO_H

#define DS_THERMO_T_FROZEN 1000.0 /* [K] */

/* The fuel surrogate (fixed: C12H23) and air (O2 + 3.773 N2). */
#define DS_FUEL_C 12.0
#define DS_FUEL_H 23.0

typedef struct ds_gas_props {
    double R;     /* gas constant [J/(kg K)] */
    double u;     /* specific internal energy [J/kg] */
    double h;     /* specific enthalpy [J/kg] */
    double cp;    /* dh/dT at constant p, composition frozen [J/(kg K)] */
    double cv;    /* du/dT [J/(kg K)] */
    double gamma; /* cp/cv [-] */
    double du_dT; /* partial derivatives at the equilibrium composition */
    double du_dp; /* [J/(kg Pa)] (0 when frozen) */
    double du_dF; /* [J/kg] */
    double dR_dT; /* [J/(kg K^2)] */
    double dR_dp; /* [J/(kg K Pa)] */
    double dR_dF; /* [J/(kg K)] */
} ds_gas_props;

/* Stoichiometric fuel/air mass ratio F_s of the surrogate in air [-]. */
double ds_thermo_stoich_far(void);

/* Molar mass of the surrogate [kg/mol]. */
double ds_thermo_fuel_molar_mass(void);

/* The temperature range of the property polynomials [K]; outside it the
 * properties are held (see ds_thermo_props). */
#define DS_THERMO_T_MIN 200.0
#define DS_THERMO_T_MAX 4000.0

/* Which range limits ds_thermo_props() applied (a bit mask). */
enum {
    DS_THERMO_CLAMP_T_LOW = 1,  /* T below DS_THERMO_T_MIN: cv, R held, u continued linearly */
    DS_THERMO_CLAMP_T_HIGH = 2, /* T above DS_THERMO_T_MAX: likewise */
    DS_THERMO_CLAMP_F = 4       /* F above 3 F_s: properties of F = 3 F_s */
};

/* Properties at temperature T [K] (200..4000, clamped, documented), pressure
 * p [Pa] and burned-fuel/air ratio F [-] (0..3 F_s).  dissociation != 0
 * applies the equilibrium correction above DS_THERMO_T_FROZEN.  No
 * allocation; at most one log call.  Returns the DS_THERMO_CLAMP_* bits of
 * the limits it applied (0 inside the ranges), for the caller to count. */
int ds_thermo_props(double T, double p, double F, int dissociation, ds_gas_props *out);

/* Absolute specific enthalpy [J/kg] of liquid fuel at T_fuel [K] such that
 * burning 1 kg of it in air at 298.15 K to frozen products with water as
 * vapour releases lhv [J/kg].  c_liquid [J/(kg K)] is the liquid's specific
 * heat. */
double ds_thermo_fuel_enthalpy(double lhv, double t_fuel, double c_liquid);

/* Species-level access for tests and the table generator. */
typedef enum ds_species {
    DS_SP_N2,
    DS_SP_O2,
    DS_SP_CO2,
    DS_SP_H2O,
    DS_SP_CO,
    DS_SP_H2,
    DS_SP_OH,
    DS_SP_H,
    DS_SP_O,
    DS_SP_N,
    DS_SP_NO,
    DS_SP_COUNT
} ds_species;

/* Molar cp/R, h/(R T), s0/R of one species at T [K] (NASA-7). */
void ds_species_nasa(ds_species s, double T, double *cp_r, double *h_rt, double *s_r);
double ds_species_molar_mass(ds_species s); /* [kg/mol] */

#define DS_R_UNIVERSAL 8.314462618 /* J/(mol K), CODATA 2018 */

#endif
