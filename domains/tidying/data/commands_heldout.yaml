# Held-out command set (issue 14): written from the paper's dialogs (Sec. 6.2) and from how people
# talk to a helper at a table, BEFORE the parser was run on it and without reading the development
# set (commands.yaml) beyond its slot conventions. Never tune the parser to this file: fix the
# parser on commands.yaml and report this file's score as it comes out.
# Slots not listed must stay empty; a compound command lists one slot set per clause.
phrasings:
  # the paper's own dialogs
  - say: Get me a block
    slots: [{action: get, object: block}]
  - say: Put it in the corner, put it in the corner
    slots: [{action: put, object: it, target: corner}, {action: put, object: it, target: corner}]
  - say: Get the Pink block and put it in the upper left hand corner.
    slots: [{action: get, object: block, object_description: pink},
            {action: put, object: it, target: corner, target_description: top_left}]
  - say: This is tidy
    slots: [{action: label, label: true}]
  - say: Please pickup the blue block
    slots: [{action: get, object: block, object_description: blue}]
  # getting things
  - say: can you grab the yellow basket for me
    slots: [{action: get, object: basket, object_description: yellow}]
  - say: pick up that pink basket
    slots: [{action: get, object: basket, object_description: pink}]
  - say: go get the blue one
    slots: [{action: get, object: object, object_description: blue}]
  - say: take the yellow block please
    slots: [{action: get, object: block, object_description: yellow}]
  - say: would you fetch me the pink block
    slots: [{action: get, object: block, object_description: pink}]
  - say: grab a basket
    slots: [{action: get, object: basket}]
  - say: pick up a block
    slots: [{action: get, object: block}]
  - say: get the blue cube
    slots: [{action: get, object: block, object_description: blue}]
  - say: now the yellow one
    slots: [{action: get, object: object, object_description: yellow}]
  - say: pick that up
    slots: [{action: get, object: it}]
  - say: hold the pink basket
    slots: [{action: get, object: basket, object_description: pink}]
  - say: get the yellow bin
    slots: [{action: get, object: basket, object_description: yellow}]
  # putting things
  - say: put it in the top left corner
    slots: [{action: put, object: it, target: corner, target_description: top_left}]
  - say: place it in the bottom right corner please
    slots: [{action: put, object: it, target: corner, target_description: bottom_right}]
  - say: drop it in the upper right hand corner
    slots: [{action: put, object: it, target: corner, target_description: top_right}]
  - say: put that in the lower left corner
    slots: [{action: put, object: it, target: corner, target_description: bottom_left}]
  - say: leave it in the top right
    slots: [{action: put, object: it, target: corner, target_description: top_right}]
  - say: set it down in the bottom left
    slots: [{action: put, object: it, target: corner, target_description: bottom_left}]
  - say: put it in the middle
    slots: [{action: put, object: it, target: middle}]
  - say: put it in the centre of the table
    slots: [{action: put, object: it, target: middle}]
  - say: place it next to the blue basket
    slots: [{action: put, object: it, target: object, target_description: blue basket}]
  - say: put it beside the yellow block
    slots: [{action: put, object: it, target: object, target_description: yellow block}]
  - say: drop it near the pink basket
    slots: [{action: put, object: it, target: object, target_description: pink basket}]
  - say: put it down there
    slots: [{action: put, object: it}]
  - say: just drop it
    slots: [{action: put, object: it}]
  - say: into the corner
    slots: [{action: put, target: corner}]
  - say: in the top left corner
    slots: [{action: put, target: corner, target_description: top_left}]
  - say: the bottom right corner please
    slots: [{action: put, target: corner, target_description: bottom_right}]
  - say: put it in the same corner
    slots: [{action: put, object: it, target: corner}]
  # moving in one go
  - say: move the pink block to the top right corner
    slots: [{action: move, object: block, object_description: pink, target: corner, target_description: top_right}]
  - say: bring the yellow basket to the lower right corner
    slots: [{action: move, object: basket, object_description: yellow, target: corner,
             target_description: bottom_right}]
  - say: carry the blue block over to the bottom left
    slots: [{action: move, object: block, object_description: blue, target: corner, target_description: bottom_left}]
  - say: move the blue basket next to the blue block
    slots: [{action: move, object: basket, object_description: blue, target: object,
             target_description: blue block}]
  - say: shift the yellow block to the middle
    slots: [{action: move, object: block, object_description: yellow, target: middle}]
  - say: move the pink one into the corner
    slots: [{action: move, object: object, object_description: pink, target: corner}]
  - say: take the blue basket and put it in the top left corner
    slots: [{action: get, object: basket, object_description: blue},
            {action: put, object: it, target: corner, target_description: top_left}]
  - say: pick up the yellow block then put it next to the pink block
    slots: [{action: get, object: block, object_description: yellow},
            {action: put, object: it, target: object, target_description: pink block}]
  - say: grab the pink basket and drop it in the lower right corner
    slots: [{action: get, object: basket, object_description: pink},
            {action: put, object: it, target: corner, target_description: bottom_right}]
  - say: could you move the yellow cube to the upper left corner
    slots: [{action: move, object: block, object_description: yellow, target: corner,
             target_description: top_left}]
  - say: put the blue block in the top right corner
    slots: [{action: put, object: block, object_description: blue, target: corner, target_description: top_right}]
  - say: place the pink basket in the bottom left corner
    slots: [{action: put, object: basket, object_description: pink, target: corner,
             target_description: bottom_left}]
  # labels and corrections
  - say: that looks tidy
    slots: [{action: label, label: true}]
  - say: this looks neat now
    slots: [{action: label, label: true}]
  - say: perfect, that's done
    slots: [{action: label, label: true}]
  - say: good job
    slots: [{action: label, label: true}]
  - say: this is not tidy
    slots: [{action: label, label: false}]
  - say: no, that's wrong
    slots: [{action: label, label: false}]
  - say: it's still messy
    slots: [{action: label, label: false}]
  - say: that is not what I wanted
    slots: [{action: label, label: false}]
  - say: this isn't tidy at all
    slots: [{action: label, label: false}]
  - say: nice, the table is clean
    slots: [{action: label, label: true}]
  # slips and fillers people make
  - say: um get the yelow block
    slots: [{action: get, object: block, object_description: yellow}]
  - say: put it in the uper right corner
    slots: [{action: put, object: it, target: corner, target_description: top_right}]
  - say: okay now pick up the pink block
    slots: [{action: get, object: block, object_description: pink}]
  - say: alright, put it in the bottom left hand corner
    slots: [{action: put, object: it, target: corner, target_description: bottom_left}]
  - say: hmm, grab the blue basket
    slots: [{action: get, object: basket, object_description: blue}]
  - say: and the yellow basket goes in the top right corner
    slots: [{action: put, object: basket, object_description: yellow, target: corner,
             target_description: top_right}]
