# Engineering scores of Rosenberger et al., Table 3, for the built-in vehicles that are in their
# 18-car benchmark (their fleet, their real data from AMS/ADAC tests, their reference model). Used only to
# compare rankings (validation), never as an input. Tesla Model S 85D is not in Table 3.
source: "Rosenberger et al., Scientific benchmarking: engineering quality evaluation of electric vehicle concepts, Table 3"
engineering_score:
  tesla_m3_srp_2021: 80.2
  mb_eqs580_2021: 68.8
  vw_id3_properf_2020: 68.5
  hyundai_ioniq5_726_awd_2021: 61.3
  peugeot_e208_2020: 59.4
  jaguar_ipace_ev400_2018: 43.9
  renault_zoe_r135_ze50_2019: 43.4
  audi_etron55_2019: 33.9
