# Table of contents (format jb-book). Only these files are built.
format: jb-book
root: book/intro
parts:
  - caption: The model
    chapters:
      - file: book/model
  - caption: Chapters
    numbered: true          # chapter numbers 1-11, figures numbered per chapter (Fig. 7.2)
    chapters:
      - file: notebooks/01_cole_cole
      - file: notebooks/02_elements
      - file: notebooks/03_cell_floquet
      - file: notebooks/04_seismic
      - file: notebooks/05_moving_loads
      - file: notebooks/06_interaction
      - file: notebooks/07_example
      - file: notebooks/08_time_domain
        sections:
          - file: notebooks/08b_beyond
      - file: notebooks/09_claim_map
      - file: notebooks/10_stability
      - file: notebooks/11_stiff_contact
  - caption: Reference
    chapters:
      - file: book/parameters
      - file: book/api
      - file: book/reproduce
      - file: book/references
