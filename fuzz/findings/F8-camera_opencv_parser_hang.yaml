%YAML:1.0
---N9yar$st%YAML:1.
-0--N9yar$stick10In: !!opencvcolsr, [[[[[[[[[[[, 0, 0. ick10In: !!opencvcolsr, [[[[[[[[[[[, 0, 0. ]
