# Bad study: binary garbage after this line.
‰PNG

t½À@b+F~kÍëùèÇýbÎ-øw
ˆÐòÂ:„1 ÅÁ7­x,þjH úcKéã’¶ÚEQ1 ¶ýežL¶‘$p°|—¯pˆØ‚À˜ÕYÊ;UgR™;Â¯WßvGÑäÐÕ)#“0+6¸NùL aG®Å=™³¦»ÿkX[¬Üâ=*frþòOÃ>7ç@á.ñÉ¸éseä97lºÝ/fu¥Äd”—(¤Îr—(Ö½¤š¶—7dø½ÁŸi”ËÄ¶¹Údú)‰S#ÿ