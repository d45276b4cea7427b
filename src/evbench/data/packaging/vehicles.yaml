# Package facts of the built-in vehicles that the spec sheet does not carry (Rosenberger et al. §2.2.1 takes them
# from the real vehicle). Only what is publicly described is given here; everything else falls back to
# the documented defaults of evbench.design.packaging.defaults and is recorded as an assumption.
# integration: highfloor | lowfloor | mixedfloor; second_level: cells above the underbody under the rear
# seat; cell_height_mm: installed cell height.
tesla_m3_srp_2021: {integration: highfloor, cell_height_mm: 70, note: "21700 cells in a flat floor pack"}
mb_eqs580_2021: {integration: highfloor, note: "flat floor pack of a dedicated BEV platform"}
vw_id3_properf_2020: {integration: highfloor, note: "MEB flat floor pack"}
hyundai_ioniq5_726_awd_2021: {integration: highfloor, note: "E-GMP flat floor pack"}
peugeot_e208_2020: {integration: lowfloor, note: "CMP/e-CMP battery in the tunnel and under the seats (H shape)"}
jaguar_ipace_ev400_2018: {integration: highfloor, note: "flat floor pack"}
renault_zoe_r135_ze50_2019: {integration: highfloor, note: "flat pack under the whole floor, raised seating"}
audi_etron55_2019: {integration: highfloor, second_level: true, note: "floor pack with an upper module level at the rear"}
tesla_ms_85d_2015: {integration: highfloor, note: "flat floor pack"}
